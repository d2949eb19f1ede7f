#version 450

layout(set = 0, binding = 0, std140) uniform Globals
{
    layout(row_major) mat4 worldViewProj;
    vec4 highlight;
    float exposure;
    vec3 shadowTint;
} globals;

layout(location = 0) in vec4 a_POSITION0;

void main()
{
    gl_Position = globals.worldViewProj * a_POSITION0;
}

