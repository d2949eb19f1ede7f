#version 330

layout(std140) uniform Globals
{
    layout(row_major) mat4 worldViewProj;
    vec4 tint;
    float detailStrength;
    vec4 lantern_pixel_offset;
} globals;

in vec2 v_TEXCOORD0;
layout(location = 0) out vec4 o_COLOR0;

void main()
{
    float _119 = ((v_TEXCOORD0.x + v_TEXCOORD0.y) * (v_TEXCOORD0.x + v_TEXCOORD0.y)) * globals.detailStrength;
    vec4 _128 = mix(globals.tint, vec4(_119, _119, _119, 1.0), vec4(0.25));
    _128.w = 1.0;
    o_COLOR0 = _128;
}

