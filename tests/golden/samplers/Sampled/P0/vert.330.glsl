#version 330

layout(std140) uniform Globals
{
    layout(row_major) mat4 worldViewProj;
    vec3 eyePosition;
    vec4 lantern_pixel_offset;
} globals;

layout(location = 0) in vec4 a_POSITION0;
layout(location = 2) in vec3 a_NORMAL0;
layout(location = 8) in vec2 a_TEXCOORD0;
out vec2 v_TEXCOORD0;
out vec3 v_TEXCOORD1;
out vec3 v_TEXCOORD2;

mat4 spvWorkaroundRowMajor(mat4 wrap) { return wrap; }

void main()
{
    vec4 _201 = spvWorkaroundRowMajor(globals.worldViewProj) * a_POSITION0;
    vec2 _183 = globals.lantern_pixel_offset.xy * (vec2(1.0, 0.9921875) * _201.w) + _201.xy;
    vec4 _262 = _201;
    _262.x = _183.x;
    _262.y = _183.y;
    gl_Position = _262;
    v_TEXCOORD0 = a_TEXCOORD0;
    v_TEXCOORD1 = a_NORMAL0;
    v_TEXCOORD2 = a_POSITION0.xyz - globals.eyePosition;
    gl_Position.z = 2.0 * gl_Position.z - gl_Position.w;
}

