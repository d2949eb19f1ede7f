#version 120

uniform vec4 Globals[15];
attribute vec4 a_POSITION0;
attribute vec2 a_TEXCOORD0;
varying vec2 v_TEXCOORD0;

void main()
{
    vec4 _153 = a_POSITION0 * mat4(Globals[0], Globals[1], Globals[2], Globals[3]);
    vec2 _143 = Globals[14].xy * (vec2(1.0, 0.9921875) * _153.w) + _153.xy;
    vec4 _157 = _153;
    _157.x = _143.x;
    _157.y = _143.y;
    gl_Position = _157;
    v_TEXCOORD0 = a_TEXCOORD0;
    gl_Position.z = 2.0 * gl_Position.z - gl_Position.w;
}

