#version 330

layout(std140) uniform Globals
{
    vec4 spriteColor;
    vec2 spriteCenter;
    vec2 spriteRadius;
    float spriteOpacity;
    float glowSpread;
    vec4 skyTop;
    vec4 skyHorizon;
    layout(row_major) mat4 MatrixTransform;
    vec4 lantern_pixel_offset;
} globals;

uniform sampler2D TextureSampler;

in vec4 v_COLOR0;
in vec2 v_TEXCOORD0;
layout(location = 0) out vec4 o_COLOR0;

void main()
{
    float _240 = (globals.spriteOpacity * (1.0 - smoothstep(0.4000000059604644775390625, 1.0, length((v_TEXCOORD0 - globals.spriteCenter) / (globals.spriteRadius * 1.0))))) * v_COLOR0.w;
    o_COLOR0 = vec4(vec4((globals.spriteColor.xyz * texture(TextureSampler, v_TEXCOORD0).xyz) * v_COLOR0.xyz, _240).xyz * _240, 0.0);
}

