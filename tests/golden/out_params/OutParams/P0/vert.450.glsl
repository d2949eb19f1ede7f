#version 450

layout(set = 0, binding = 0, std140) uniform Globals
{
    layout(row_major) mat4 worldViewProj;
    vec4 tint;
} globals;

layout(location = 0) in vec4 a_POSITION0;
layout(location = 2) in vec3 a_NORMAL0;
layout(location = 0) out vec3 v_TEXCOORD0;
layout(location = 10) out vec4 v_COLOR0;

void main()
{
    gl_Position = globals.worldViewProj * a_POSITION0;
    v_TEXCOORD0 = a_NORMAL0;
    v_COLOR0 = clamp(vec4((a_NORMAL0 * 0.5) + vec3(0.5), 1.0), vec4(0.0), vec4(1.0));
}

