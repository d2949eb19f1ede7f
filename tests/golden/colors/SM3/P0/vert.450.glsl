#version 450

layout(set = 0, binding = 0, std140) uniform Globals
{
    layout(row_major) mat4 worldViewProj;
    vec4 specularColor;
} globals;

layout(location = 0) in vec4 a_POSITION0;
layout(location = 3) in vec4 a_COLOR0;
layout(location = 10) out vec4 v_COLOR0;

void main()
{
    gl_Position = globals.worldViewProj * a_POSITION0;
    v_COLOR0 = a_COLOR0 * 2.0;
}

