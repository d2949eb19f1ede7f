#version 330
#ifdef GL_ARB_shading_language_420pack
#extension GL_ARB_shading_language_420pack : require
#endif

layout(binding = 0, std140) uniform Globals
{
    layout(row_major) mat4 world;
    layout(row_major) mat4 viewProjection;
    vec4 tint;
    float gain;
} _25;

layout(location = 0) in vec3 a_POSITION0;
layout(location = 8) in vec2 a_TEXCOORD0;
out vec2 v_TEXCOORD0;
out vec3 v_TEXCOORD1;

mat4 spvWorkaroundRowMajor(mat4 wrap) { return wrap; }

void main()
{
    vec4 _90 = spvWorkaroundRowMajor(_25.world) * vec4(a_POSITION0, 1.0);
    v_TEXCOORD0 = a_TEXCOORD0;
    v_TEXCOORD1 = _90.xyz;
    gl_Position = spvWorkaroundRowMajor(_25.viewProjection) * _90;
    gl_Position.z = 2.0 * gl_Position.z - gl_Position.w;
}

