#version 120

uniform vec4 Globals[6];
attribute vec4 a_COLOR0;
attribute vec2 a_TEXCOORD0;
attribute vec4 a_POSITION0;
varying vec4 v_COLOR0;
varying vec2 v_TEXCOORD0;

void main()
{
    vec4 _157 = a_POSITION0 * mat4(Globals[1], Globals[2], Globals[3], Globals[4]);
    vec2 _146 = Globals[5].xy * (vec2(1.0, 0.9921875) * _157.w) + _157.xy;
    vec4 _160 = _157;
    _160.x = _146.x;
    _160.y = _146.y;
    gl_Position = _160;
    v_COLOR0 = a_COLOR0;
    v_TEXCOORD0 = a_TEXCOORD0;
    gl_Position.z = 2.0 * gl_Position.z - gl_Position.w;
}

