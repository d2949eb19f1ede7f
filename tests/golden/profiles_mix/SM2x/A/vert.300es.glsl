#version 300 es

layout(std140) uniform Globals
{
    layout(row_major) mat4 WorldViewProj;
} globals;

layout(location = 0) in vec4 a_POSITION0;

highp mat4 spvWorkaroundRowMajor(highp mat4 wrap) { return wrap; }
mediump mat4 spvWorkaroundRowMajorMP(mediump mat4 wrap) { return wrap; }

void main()
{
    gl_Position = spvWorkaroundRowMajor(globals.WorldViewProj) * a_POSITION0;
    gl_Position.z = 2.0 * gl_Position.z - gl_Position.w;
}

