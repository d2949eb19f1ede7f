#version 120

uniform vec4 Globals[5];
attribute vec4 a_POSITION0;

void main()
{
    vec4 _103 = a_POSITION0 * mat4(Globals[0], Globals[1], Globals[2], Globals[3]);
    vec2 _93 = Globals[4].xy * (vec2(1.0, 0.9921875) * _103.w) + _103.xy;
    vec4 _106 = _103;
    _106.x = _93.x;
    _106.y = _93.y;
    gl_Position = _106;
    gl_Position.z = 2.0 * gl_Position.z - gl_Position.w;
}

