#version 330

layout(std140) uniform Globals
{
    layout(row_major) mat4 worldViewProj;
    vec4 lantern_pixel_offset;
} globals;

layout(location = 0) in vec4 a_POSITION0;
layout(location = 2) in vec3 a_NORMAL0;
layout(location = 8) in vec2 a_TEXCOORD0;
layout(location = 3) in vec4 a_COLOR0;
out vec2 v_TEXCOORD0;
out vec3 v_TEXCOORD1;
out vec4 v_COLOR0;
out float v_TEXCOORD3;

mat4 spvWorkaroundRowMajor(mat4 wrap) { return wrap; }

void main()
{
    vec4 _227 = spvWorkaroundRowMajor(globals.worldViewProj) * a_POSITION0;
    vec2 _205 = globals.lantern_pixel_offset.xy * (vec2(1.0, 0.9921875) * _227.w) + _227.xy;
    vec4 _285 = _227;
    _285.x = _205.x;
    _285.y = _205.y;
    gl_Position = _285;
    v_TEXCOORD0 = a_TEXCOORD0;
    v_TEXCOORD1 = a_NORMAL0;
    v_COLOR0 = clamp(a_COLOR0, vec4(0.0), vec4(1.0));
    v_TEXCOORD3 = _227.z / _227.w;
    gl_Position.z = 2.0 * gl_Position.z - gl_Position.w;
}

