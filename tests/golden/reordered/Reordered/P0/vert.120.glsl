#version 120
#ifdef GL_ARB_shading_language_420pack
#extension GL_ARB_shading_language_420pack : require
#endif

uniform vec4 Globals[4];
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
    vec4 _194 = a_POSITION0 * mat4(Globals[0], Globals[1], Globals[2], Globals[3]);
    gl_Position = _194;
    v_TEXCOORD0 = a_TEXCOORD0;
    v_TEXCOORD1 = a_NORMAL0;
    v_COLOR0 = clamp(a_COLOR0, vec4(0.0), vec4(1.0));
    v_TEXCOORD3 = _194.z / _194.w;
    gl_Position.z = 2.0 * gl_Position.z - gl_Position.w;
}

