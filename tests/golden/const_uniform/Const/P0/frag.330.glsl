#version 330

layout(std140) uniform Globals
{
    layout(row_major) mat4 worldViewProj;
    vec4 highlight;
    float exposure;
    vec3 shadowTint;
    vec4 lantern_pixel_offset;
} globals;

layout(location = 0) out vec4 o_COLOR0;

void main()
{
    o_COLOR0 = vec4(((globals.highlight.xyz * globals.exposure) * 0.5) + globals.shadowTint, globals.highlight.w);
}

