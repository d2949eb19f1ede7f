#version 330

layout(std140) uniform Globals
{
    layout(row_major) mat4 worldViewProj;
    vec4 tint;
    vec4 lantern_pixel_offset;
} globals;

layout(location = 0) in vec4 a_POSITION0;
layout(location = 2) in vec3 a_NORMAL0;
out vec3 v_TEXCOORD0;
out vec4 v_COLOR0;

mat4 spvWorkaroundRowMajor(mat4 wrap) { return wrap; }

void main()
{
    vec4 _170 = spvWorkaroundRowMajor(globals.worldViewProj) * a_POSITION0;
    vec2 _156 = globals.lantern_pixel_offset.xy * (vec2(1.0, 0.9921875) * _170.w) + _170.xy;
    vec4 _182 = _170;
    _182.x = _156.x;
    _182.y = _156.y;
    gl_Position = _182;
    v_TEXCOORD0 = a_NORMAL0;
    v_COLOR0 = clamp(vec4((a_NORMAL0 * 0.5) + vec3(0.5), 1.0), vec4(0.0), vec4(1.0));
    gl_Position.z = 2.0 * gl_Position.z - gl_Position.w;
}

