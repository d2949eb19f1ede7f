#version 100

uniform vec4 Globals[5];
attribute vec4 a_POSITION0;
attribute vec3 a_NORMAL0;
varying vec3 v_TEXCOORD0;

void main()
{
    gl_Position = (a_POSITION0 + vec4(a_NORMAL0 * 0.0500000007450580596923828125, 0.0)) * mat4(Globals[0], Globals[1], Globals[2], Globals[3]);
    v_TEXCOORD0 = (-a_NORMAL0).xyz;
    gl_Position.z = 2.0 * gl_Position.z - gl_Position.w;
}

