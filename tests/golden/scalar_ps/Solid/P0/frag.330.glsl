#version 330

layout(std140) uniform Globals
{
    vec2 scroll;
    vec4 lantern_pixel_offset;
} globals;

layout(location = 0) out vec4 o_COLOR0;

void main()
{
    o_COLOR0 = vec4(globals.scroll, 0.0, 1.0);
}

