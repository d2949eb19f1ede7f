#version 330

layout(std140) uniform Globals
{
    float Script;
    float GlowStrength;
    layout(row_major) mat4 MatrixTransform;
    vec4 lantern_pixel_offset;
} globals;

uniform sampler2D SceneSampler;

in vec2 v_TEXCOORD0;
layout(location = 0) out vec4 o_COLOR0;

void main()
{
    o_COLOR0 = texture(SceneSampler, v_TEXCOORD0) * globals.GlowStrength;
}

