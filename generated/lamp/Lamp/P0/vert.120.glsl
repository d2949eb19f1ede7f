#version 120
#ifdef GL_ARB_shading_language_420pack
#extension GL_ARB_shading_language_420pack : require
#endif

uniform vec4 Globals[15];
attribute vec3 a_POSITION0;
attribute vec2 a_TEXCOORD0;
varying vec2 v_TEXCOORD0;
varying vec4 v_TEXCOORD1;
varying vec3 v_TEXCOORD2;

void main()
{
    vec4 _168 = vec4(a_POSITION0, 1.0) * mat4(Globals[0], Globals[1], Globals[2], Globals[3]);
    vec4 _173 = _168 / vec4(_168.w);
    gl_Position = _173 * mat4(Globals[4], Globals[5], Globals[6], Globals[7]);
    v_TEXCOORD0 = a_TEXCOORD0;
    v_TEXCOORD1 = _173;
    v_TEXCOORD2 = normalize(Globals[9].xyz - _173.xyz);
    gl_Position.z = 2.0 * gl_Position.z - gl_Position.w;
}

