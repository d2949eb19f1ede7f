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

in vec4 v_COLOR0;
in vec2 v_TEXCOORD0;
layout(location = 0) out vec4 o_COLOR0;

void main()
{
    o_COLOR0 = vec4((globals.spriteColor.xyz * v_COLOR0.xyz) * ((1.0 - smoothstep(0.4000000059604644775390625, 1.0, length((v_TEXCOORD0 - globals.spriteCenter) / (globals.spriteRadius * globals.glowSpread)))) * 0.5), 0.0);
}

