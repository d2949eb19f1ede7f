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

layout(location = 0) out vec4 o_COLOR0;

void main()
{
    o_COLOR0 = globals.Tint.xyzw;
}

