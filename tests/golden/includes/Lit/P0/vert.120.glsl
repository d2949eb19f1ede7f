#version 120
#ifdef GL_ARB_shading_language_420pack
#extension GL_ARB_shading_language_420pack : require
#endif

uniform vec4 Globals[10];
attribute vec4 a_POSITION0;
attribute vec3 a_NORMAL0;
attribute vec2 a_TEXCOORD0;
varying vec2 v_TEXCOORD0;
varying vec3 v_TEXCOORD1;

void main()
{
    mat4 _162 = transpose(mat4(Globals[0], Globals[1], Globals[2], Globals[3]));
    gl_Position = (a_POSITION0 * mat4(Globals[0], Globals[1], Globals[2], Globals[3])) * mat4(Globals[4], Globals[5], Globals[6], Globals[7]);
    v_TEXCOORD0 = a_TEXCOORD0;
    v_TEXCOORD1 = mat3(_162[0].xyz, _162[1].xyz, _162[2].xyz) * a_NORMAL0;
    gl_Position.z = 2.0 * gl_Position.z - gl_Position.w;
}

