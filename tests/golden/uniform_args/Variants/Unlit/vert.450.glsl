#version 450

layout(set = 0, binding = 0, std140) uniform Globals
{
    layout(row_major) mat4 worldViewProj;
    vec4 baseColor;
} globals;

layout(location = 0) in vec4 a_POSITION0;
layout(location = 2) in vec3 a_NORMAL0;
layout(location = 0) out vec3 v_TEXCOORD0;

void main()
{
    gl_Position = globals.worldViewProj * (a_POSITION0 + vec4(a_NORMAL0 * 0.0500000007450580596923828125, 0.0));
    v_TEXCOORD0 = (-a_NORMAL0).xyz;
}

