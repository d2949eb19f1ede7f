#version 330

layout(std140) uniform Globals
{
    layout(row_major) mat4 worldViewProj;
    vec4 tint;
    float glow;
    float lantern_passCount;
    vec4 lantern_pixel_offset;
} globals;

layout(location = 0) in vec4 a_POSITION0;
layout(location = 8) in vec2 a_TEXCOORD0;
out vec2 v_TEXCOORD0;

mat4 spvWorkaroundRowMajor(mat4 wrap) { return wrap; }

void main()
{
    vec4 _151 = spvWorkaroundRowMajor(globals.worldViewProj) * a_POSITION0;
    vec2 _137 = globals.lantern_pixel_offset.xy * (vec2(1.0, 0.9921875) * _151.w) + _151.xy;
    vec4 _184 = _151;
    _184.x = _137.x;
    _184.y = _137.y;
    gl_Position = _184;
    v_TEXCOORD0 = a_TEXCOORD0;
    gl_Position.z = 2.0 * gl_Position.z - gl_Position.w;
}

