#version 120

uniform vec4 Globals[6];
attribute vec4 a_POSITION0;
attribute vec4 a_COLOR0;
attribute vec2 a_TEXCOORD0;
varying vec4 v_COLOR0;
varying vec2 v_TEXCOORD0;

void main()
{
    vec4 _183 = a_POSITION0 * mat4(Globals[0], Globals[1], Globals[2], Globals[3]);
    vec2 _165 = Globals[5].xy * (vec2(1.0, 0.9921875) * _183.w) + _183.xy;
    vec4 _218 = _183;
    _218.x = _165.x;
    _218.y = _165.y;
    gl_Position = _218;
    v_COLOR0 = clamp(a_COLOR0 * Globals[4], vec4(0.0), vec4(1.0));
    v_TEXCOORD0 = a_TEXCOORD0;
    gl_Position.z = 2.0 * gl_Position.z - gl_Position.w;
}

