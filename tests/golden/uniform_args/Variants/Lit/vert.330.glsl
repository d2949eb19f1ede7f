#version 330

vec3 _201;

layout(std140) uniform Globals
{
    layout(row_major) mat4 worldViewProj;
    vec4 baseColor;
    vec4 lantern_pixel_offset;
} globals;

layout(location = 0) in vec4 a_POSITION0;
layout(location = 2) in vec3 a_NORMAL0;
out vec3 v_TEXCOORD0;

mat4 spvWorkaroundRowMajor(mat4 wrap) { return wrap; }

void main()
{
    vec4 _167 = spvWorkaroundRowMajor(globals.worldViewProj) * a_POSITION0;
    vec2 _147 = globals.lantern_pixel_offset.xy * (vec2(1.0, 0.9921875) * _167.w) + _167.xy;
    vec4 _194 = _167;
    _194.x = _147.x;
    _194.y = _147.y;
    gl_Position = _194;
    v_TEXCOORD0 = vec3(a_NORMAL0.x, a_NORMAL0.y, a_NORMAL0.z);
    gl_Position.z = 2.0 * gl_Position.z - gl_Position.w;
}

