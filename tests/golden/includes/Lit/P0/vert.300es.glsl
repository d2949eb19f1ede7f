#version 300 es

layout(std140) uniform Globals
{
    layout(row_major) mat4 world;
    layout(row_major) mat4 viewProjection;
    vec3 lightDirection;
    vec4 lightColor;
} globals;

layout(location = 0) in vec4 a_POSITION0;
layout(location = 2) in vec3 a_NORMAL0;
layout(location = 8) in vec2 a_TEXCOORD0;
out vec2 v_TEXCOORD0;
out vec3 v_TEXCOORD1;

highp mat4 spvWorkaroundRowMajor(highp mat4 wrap) { return wrap; }
mediump mat4 spvWorkaroundRowMajorMP(mediump mat4 wrap) { return wrap; }

void main()
{
    gl_Position = spvWorkaroundRowMajor(globals.viewProjection) * (spvWorkaroundRowMajor(globals.world) * a_POSITION0);
    v_TEXCOORD0 = a_TEXCOORD0;
    v_TEXCOORD1 = mat3(spvWorkaroundRowMajor(globals.world)[0].xyz, spvWorkaroundRowMajor(globals.world)[1].xyz, spvWorkaroundRowMajor(globals.world)[2].xyz) * a_NORMAL0;
    gl_Position.z = 2.0 * gl_Position.z - gl_Position.w;
}

