#version 330

layout(std140) uniform Globals
{
    float Strength;
    float Fade;
    layout(row_major) mat4 MatrixTransform;
    vec4 lantern_pixel_offset;
} globals;

uniform sampler2D OverlaySampler;

in vec2 v_TEXCOORD0;
layout(location = 0) out vec4 o_COLOR0;

void main()
{
    o_COLOR0 = texture(OverlaySampler, v_TEXCOORD0) * globals.Fade;
}

