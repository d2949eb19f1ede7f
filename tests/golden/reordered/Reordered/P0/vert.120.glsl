#version 120

uniform vec4 Globals[5];
attribute vec4 a_POSITION0;
attribute vec3 a_NORMAL0;
attribute vec2 a_TEXCOORD0;
attribute vec4 a_COLOR0;
varying vec2 v_TEXCOORD0;
varying vec3 v_TEXCOORD1;
varying vec4 v_COLOR0;
varying float v_TEXCOORD3;

void main()
{
    vec4 _227 = a_POSITION0 * mat4(Globals[0], Globals[1], Globals[2], Globals[3]);
    vec2 _205 = Globals[4].xy * (vec2(1.0, 0.9921875) * _227.w) + _227.xy;
    vec4 _285 = _227;
    _285.x = _205.x;
    _285.y = _205.y;
    gl_Position = _285;
    v_TEXCOORD0 = a_TEXCOORD0;
    v_TEXCOORD1 = a_NORMAL0;
    v_COLOR0 = clamp(a_COLOR0, vec4(0.0), vec4(1.0));
    v_TEXCOORD3 = _227.z / _227.w;
    gl_Position.z = 2.0 * gl_Position.z - gl_Position.w;
}

