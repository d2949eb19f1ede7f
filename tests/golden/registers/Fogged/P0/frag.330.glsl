#version 330

layout(std140) uniform Globals
{
    layout(row_major) mat4 worldViewProj;
    vec4 fogColor;
    float fogDensity;
    vec4 ambient;
    vec4 unregistered;
    vec4 lantern_pixel_offset;
} globals;

uniform sampler2D baseSampler;
uniform sampler2D maskSampler;
uniform sampler2D freeSampler;

in vec2 v_TEXCOORD0;
in float v_TEXCOORD1;
layout(location = 0) out vec4 o_COLOR0;

void main()
{
    o_COLOR0 = mix(globals.fogColor, (texture(freeSampler, v_TEXCOORD0) * globals.ambient + (texture(baseSampler, v_TEXCOORD0) * texture(maskSampler, v_TEXCOORD0).w)) + globals.unregistered, vec4(clamp(v_TEXCOORD1, 0.0, 1.0)));
}

