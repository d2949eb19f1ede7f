#version 330

layout(std140) uniform Globals
{
    vec2 halfPixel;
} globals;

layout(location = 0) in vec3 a_POSITION0;
layout(location = 8) in vec2 a_TEXCOORD0;
out vec2 v_TEXCOORD0;

void main()
{
    gl_Position = vec4(a_POSITION0, 1.0);
    v_TEXCOORD0 = a_TEXCOORD0 + globals.halfPixel;
    gl_Position.z = 2.0 * gl_Position.z - gl_Position.w;
}

