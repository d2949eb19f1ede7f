#version 330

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
    vec4 _168 = spvWorkaroundRowMajor(globals.worldViewProj) * (a_POSITION0 + vec4(a_NORMAL0 * 0.0500000007450580596923828125, 0.0));
    vec2 _148 = globals.lantern_pixel_offset.xy * (vec2(1.0, 0.9921875) * _168.w) + _168.xy;
    vec4 _195 = _168;
    _195.x = _148.x;
    _195.y = _148.y;
    gl_Position = _195;
    v_TEXCOORD0 = (-a_NORMAL0).xyz;
    gl_Position.z = 2.0 * gl_Position.z - gl_Position.w;
}

