#version 450

vec3 _157;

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
    gl_Position = globals.worldViewProj * a_POSITION0;
    v_TEXCOORD0 = vec3(a_NORMAL0.x, a_NORMAL0.y, a_NORMAL0.z);
}

