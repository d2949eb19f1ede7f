#version 300 es

layout(std140) uniform Globals
{
    layout(row_major) mat4 World;
} globals;

layout(location = 0) in vec4 a_POSITION0;
layout(location = 2) in vec3 a_NORMAL0;
out vec3 v_TEXCOORD0;

highp mat4 spvWorkaroundRowMajor(highp mat4 wrap) { return wrap; }
mediump mat4 spvWorkaroundRowMajorMP(mediump mat4 wrap) { return wrap; }

void main()
{
    gl_Position = spvWorkaroundRowMajor(globals.World) * a_POSITION0;
    v_TEXCOORD0 = (mat3x4(spvWorkaroundRowMajor(globals.World)[0], spvWorkaroundRowMajor(globals.World)[1], spvWorkaroundRowMajor(globals.World)[2]) * a_NORMAL0).xyz;
    gl_Position.z = 2.0 * gl_Position.z - gl_Position.w;
}

