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

uniform sampler2D DetailSampler;

in vec2 v_TEXCOORD0;
layout(location = 0) out vec4 o_COLOR0;

void main()
{
    o_COLOR0 = texture(DetailSampler, v_TEXCOORD0 * vec2(4.0)) * globals.Tint;
}

