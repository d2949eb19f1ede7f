#version 450

layout(set = 0, binding = 0, std140) uniform Globals
{
    layout(row_major) mat4 world;
    layout(row_major) mat4 viewProjection;
    vec4 tint;
    float gain;
} _29;

layout(set = 0, binding = 1) uniform sampler2D smp0;

layout(location = 0) in vec2 v_TEXCOORD0;
layout(location = 0) out vec4 o_COLOR0;

void main()
{
    o_COLOR0 = (texture(smp0, v_TEXCOORD0) * _29.tint) * _29.gain;
}

