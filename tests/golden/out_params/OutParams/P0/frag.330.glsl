#version 330

layout(std140) uniform Globals
{
    layout(row_major) mat4 worldViewProj;
    vec4 tint;
    vec4 lantern_pixel_offset;
} globals;

in vec3 v_TEXCOORD0;
in vec4 v_COLOR0;
layout(location = 0) out vec4 o_COLOR0;

void main()
{
    o_COLOR0 = (v_COLOR0 * globals.tint) * clamp(v_TEXCOORD0.z, 0.0, 1.0);
}

