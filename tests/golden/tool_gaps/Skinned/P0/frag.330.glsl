#version 330

layout(std140) uniform Globals
{
    layout(row_major) mat4 View;
    layout(row_major) mat4 Bones[4];
    vec4 LightColor;
    vec4 lantern_pixel_offset;
} globals;

in vec3 v_TEXCOORD0;
layout(location = 0) out vec4 o_COLOR0;

void main()
{
    o_COLOR0 = vec4(clamp(v_TEXCOORD0, vec3(0.0), vec3(1.0)), 1.0) * globals.LightColor;
}

