#version 330

layout(std140) uniform Globals
{
    layout(row_major) mat4 worldViewProj;
    vec4 baseColor;
    vec4 lantern_pixel_offset;
} globals;

in vec3 v_TEXCOORD0;
layout(location = 0) out vec4 o_COLOR0;

void main()
{
    o_COLOR0 = globals.baseColor * (floor(pow(clamp(normalize(v_TEXCOORD0).y, 0.0, 1.0), 2.0) * 3.0) * 0.3333333432674407958984375);
}

