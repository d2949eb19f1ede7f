#version 120

uniform vec4 Globals[10];
attribute vec4 a_COLOR0;
attribute vec2 a_TEXCOORD0;
attribute vec4 a_POSITION0;
varying vec4 v_COLOR0;
varying vec2 v_TEXCOORD0;

void main()
{
    vec4 _164 = a_POSITION0 * mat4(Globals[5], Globals[6], Globals[7], Globals[8]);
    vec2 _150 = Globals[9].xy * (vec2(1.0, 0.9921875) * _164.w) + _164.xy;
    vec4 _167 = _164;
    _167.x = _150.x;
    _167.y = _150.y;
    gl_Position = _167;
    v_COLOR0 = clamp(a_COLOR0, vec4(0.0), vec4(1.0));
    v_TEXCOORD0 = a_TEXCOORD0;
    gl_Position.z = 2.0 * gl_Position.z - gl_Position.w;
}

