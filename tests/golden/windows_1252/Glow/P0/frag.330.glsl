#version 330

layout(std140) uniform Globals
{
    vec4 Glow;
    layout(row_major) mat4 MatrixTransform;
    vec4 lantern_pixel_offset;
} globals;

in vec4 v_COLOR0;
layout(location = 0) out vec4 o_COLOR0;

void main()
{
    o_COLOR0 = v_COLOR0 * globals.Glow;
}

