#version 330

layout(std140) uniform Globals
{
    layout(row_major) mat4 worldViewProj;
    vec4 tint;
    float glow;
    float lantern_passCount;
    vec4 lantern_pixel_offset;
} globals;

layout(location = 0) out vec4 o_COLOR0;

void main()
{
    o_COLOR0 = globals.tint;
}

