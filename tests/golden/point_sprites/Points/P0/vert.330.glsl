#version 330

layout(std140) uniform Globals
{
    layout(row_major) mat4 WorldViewProjection;
    float PointScale;
    vec4 lantern_pixel_offset;
} globals;

layout(location = 0) in vec4 a_POSITION0;
layout(location = 3) in vec4 a_COLOR0;
out vec4 v_COLOR0;

mat4 spvWorkaroundRowMajor(mat4 wrap) { return wrap; }

void main()
{
    vec4 _164 = spvWorkaroundRowMajor(globals.WorldViewProjection) * a_POSITION0;
    vec2 _146 = globals.lantern_pixel_offset.xy * (vec2(1.0, 0.9921875) * _164.w) + _164.xy;
    vec4 _201 = _164;
    _201.x = _146.x;
    _201.y = _146.y;
    gl_Position = _201;
    gl_PointSize = globals.PointScale * a_COLOR0.w;
    v_COLOR0 = clamp(a_COLOR0, vec4(0.0), vec4(1.0));
    gl_Position.z = 2.0 * gl_Position.z - gl_Position.w;
}

