#version 450

layout(set = 0, binding = 0, std140) uniform Globals
{
    layout(row_major) mat4 WorldViewProj;
    vec4 Tint;
    float VSIndices[4];
    float PSIndices[4];
    float lantern_ShaderIndex;
} globals;

layout(location = 0) in vec4 a_POSITION0;

void main()
{
    gl_Position = globals.WorldViewProj * a_POSITION0;
}

