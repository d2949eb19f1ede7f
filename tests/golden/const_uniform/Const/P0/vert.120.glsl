#version 120

uniform vec4 Globals[8];
attribute vec4 a_POSITION0;

void main()
{
    vec4 _105 = a_POSITION0 * mat4(Globals[0], Globals[1], Globals[2], Globals[3]);
    vec2 _95 = Globals[7].xy * (vec2(1.0, 0.9921875) * _105.w) + _105.xy;
    vec4 _108 = _105;
    _108.x = _95.x;
    _108.y = _95.y;
    gl_Position = _108;
    gl_Position.z = 2.0 * gl_Position.z - gl_Position.w;
}

