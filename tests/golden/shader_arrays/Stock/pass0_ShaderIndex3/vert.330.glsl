#version 330

layout(std140) uniform Globals
{
    layout(row_major) mat4 WorldViewProj;
    vec4 Tint;
    float VSIndices[4];
    float PSIndices[4];
    float lantern_ShaderIndex;
    vec4 lantern_pixel_offset;
} globals;

layout(location = 0) in vec4 a_POSITION0;
layout(location = 8) in vec2 a_TEXCOORD0;
out vec2 v_TEXCOORD0;

mat4 spvWorkaroundRowMajor(mat4 wrap) { return wrap; }

void main()
{
    vec4 _153 = spvWorkaroundRowMajor(globals.WorldViewProj) * a_POSITION0;
    vec2 _143 = globals.lantern_pixel_offset.xy * (vec2(1.0, 0.9921875) * _153.w) + _153.xy;
    vec4 _157 = _153;
    _157.x = _143.x;
    _157.y = _143.y;
    gl_Position = _157;
    v_TEXCOORD0 = a_TEXCOORD0;
    gl_Position.z = 2.0 * gl_Position.z - gl_Position.w;
}

