#version 120

uniform vec4 Globals[15];
attribute vec4 a_POSITION0;

void main()
{
    vec4 _118 = a_POSITION0 * mat4(Globals[0], Globals[1], Globals[2], Globals[3]);
    vec2 _108 = Globals[14].xy * (vec2(1.0, 0.9921875) * _118.w) + _118.xy;
    vec4 _121 = _118;
    _121.x = _108.x;
    _121.y = _108.y;
    gl_Position = _121;
    gl_Position.z = 2.0 * gl_Position.z - gl_Position.w;
}

