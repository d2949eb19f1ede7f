#version 330

layout(std140) uniform Globals
{
    vec4 Tint;
    layout(row_major) mat4 MatrixTransform;
    vec4 lantern_pixel_offset;
} globals;

layout(location = 3) in vec4 a_COLOR0;
layout(location = 8) in vec2 a_TEXCOORD0;
layout(location = 0) in vec4 a_POSITION0;
out vec4 v_COLOR0;
out vec2 v_TEXCOORD0;

mat4 spvWorkaroundRowMajor(mat4 wrap) { return wrap; }

void main()
{
    vec4 _157 = spvWorkaroundRowMajor(globals.MatrixTransform) * a_POSITION0;
    vec2 _146 = globals.lantern_pixel_offset.xy * (vec2(1.0, 0.9921875) * _157.w) + _157.xy;
    vec4 _160 = _157;
    _160.x = _146.x;
    _160.y = _146.y;
    gl_Position = _160;
    v_COLOR0 = a_COLOR0;
    v_TEXCOORD0 = a_TEXCOORD0;
    gl_Position.z = 2.0 * gl_Position.z - gl_Position.w;
}

