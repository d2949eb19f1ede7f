#version 330

layout(std140) uniform Globals
{
    vec4 Tint;
    layout(row_major) mat4 MatrixTransform;
    vec4 lantern_pixel_offset;
} globals;

uniform sampler2D TextureSampler;

in vec4 v_COLOR0;
in vec2 v_TEXCOORD0;
layout(location = 0) out vec4 o_COLOR0;

void main()
{
    o_COLOR0 = (texture(TextureSampler, v_TEXCOORD0) * v_COLOR0) * globals.Tint;
}

