#version 330

layout(std140) uniform Globals
{
    layout(row_major) mat4 WorldViewProj;
    vec4 lantern_pixel_offset;
} globals;

layout(location = 0) in vec4 a_POSITION0;

mat4 spvWorkaroundRowMajor(mat4 wrap) { return wrap; }

void main()
{
    vec4 _103 = spvWorkaroundRowMajor(globals.WorldViewProj) * a_POSITION0;
    vec2 _93 = globals.lantern_pixel_offset.xy * (vec2(1.0, 0.9921875) * _103.w) + _103.xy;
    vec4 _106 = _103;
    _106.x = _93.x;
    _106.y = _93.y;
    gl_Position = _106;
    gl_Position.z = 2.0 * gl_Position.z - gl_Position.w;
}

