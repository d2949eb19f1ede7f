#version 100

uniform vec4 Globals[4];
attribute vec4 a_POSITION0;
attribute vec3 a_NORMAL0;
varying vec3 v_TEXCOORD0;

mat4 spvTranspose(mat4 m)
{
    return mat4(m[0][0], m[1][0], m[2][0], m[3][0], m[0][1], m[1][1], m[2][1], m[3][1], m[0][2], m[1][2], m[2][2], m[3][2], m[0][3], m[1][3], m[2][3], m[3][3]);
}

void main()
{
    mat4 _111 = spvTranspose(mat4(Globals[0], Globals[1], Globals[2], Globals[3]));
    gl_Position = a_POSITION0 * mat4(Globals[0], Globals[1], Globals[2], Globals[3]);
    v_TEXCOORD0 = ((mat4(_111[0], _111[1], _111[2], vec4(0.0)) * vec4(a_NORMAL0, 0.0))).xyz;
    gl_Position.z = 2.0 * gl_Position.z - gl_Position.w;
}

