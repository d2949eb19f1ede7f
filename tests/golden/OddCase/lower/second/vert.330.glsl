#version 330

layout(std140) uniform Globals
{
    layout(row_major) mat4 WorldViewProj;
    vec4 lantern_pixel_offset;
} globals;

layout(location = 0) in vec4 a_POSITION0;
layout(location = 8) in vec2 a_TEXCOORD0;
out vec2 v_TEXCOORD0;

mat4 spvWorkaroundRowMajor(mat4 wrap) { return wrap; }

void main()
{
    vec4 _145 = spvWorkaroundRowMajor(globals.WorldViewProj) * a_POSITION0;
    vec2 _132 = globals.lantern_pixel_offset.xy * (vec2(1.0, 0.9921875) * _145.w) + _145.xy;
    vec4 _168 = _145;
    _168.x = _132.x;
    _168.y = _132.y;
    gl_Position = _168;
    v_TEXCOORD0 = a_TEXCOORD0;
    gl_Position.z = 2.0 * gl_Position.z - gl_Position.w;
}

