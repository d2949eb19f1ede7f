#version 330

layout(std140) uniform Globals
{
    float Script;
    float GlowStrength;
    layout(row_major) mat4 MatrixTransform;
    vec4 lantern_pixel_offset;
} globals;

layout(location = 8) in vec2 a_TEXCOORD0;
layout(location = 0) in vec4 a_POSITION0;
out vec2 v_TEXCOORD0;

mat4 spvWorkaroundRowMajor(mat4 wrap) { return wrap; }

void main()
{
    vec4 _149 = spvWorkaroundRowMajor(globals.MatrixTransform) * a_POSITION0;
    vec2 _139 = globals.lantern_pixel_offset.xy * (vec2(1.0, 0.9921875) * _149.w) + _149.xy;
    vec4 _152 = _149;
    _152.x = _139.x;
    _152.y = _139.y;
    gl_Position = _152;
    v_TEXCOORD0 = a_TEXCOORD0;
    gl_Position.z = 2.0 * gl_Position.z - gl_Position.w;
}

