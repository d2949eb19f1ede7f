#version 330

layout(std140) uniform Globals
{
    layout(row_major) mat4 worldViewProj;
    vec4 materialColor;
    vec4 lantern_pixel_offset;
} globals;

layout(location = 0) in vec4 a_POSITION0;
layout(location = 3) in vec4 a_COLOR0;
layout(location = 8) in vec2 a_TEXCOORD0;
out vec4 v_COLOR0;
out vec2 v_TEXCOORD0;

mat4 spvWorkaroundRowMajor(mat4 wrap) { return wrap; }

void main()
{
    vec4 _183 = spvWorkaroundRowMajor(globals.worldViewProj) * a_POSITION0;
    vec2 _165 = globals.lantern_pixel_offset.xy * (vec2(1.0, 0.9921875) * _183.w) + _183.xy;
    vec4 _218 = _183;
    _218.x = _165.x;
    _218.y = _165.y;
    gl_Position = _218;
    v_COLOR0 = clamp(a_COLOR0 * globals.materialColor, vec4(0.0), vec4(1.0));
    v_TEXCOORD0 = a_TEXCOORD0;
    gl_Position.z = 2.0 * gl_Position.z - gl_Position.w;
}

