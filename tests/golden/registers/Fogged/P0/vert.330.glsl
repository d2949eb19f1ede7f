#version 330

layout(std140) uniform Globals
{
    layout(row_major) mat4 worldViewProj;
    vec4 fogColor;
    float fogDensity;
    vec4 ambient;
    vec4 unregistered;
    vec4 lantern_pixel_offset;
} globals;

layout(location = 0) in vec4 a_POSITION0;
layout(location = 8) in vec2 a_TEXCOORD0;
out vec2 v_TEXCOORD0;
out float v_TEXCOORD1;

mat4 spvWorkaroundRowMajor(mat4 wrap) { return wrap; }

void main()
{
    vec4 _170 = spvWorkaroundRowMajor(globals.worldViewProj) * a_POSITION0;
    vec2 _159 = globals.lantern_pixel_offset.xy * (vec2(1.0, 0.9921875) * _170.w) + _170.xy;
    vec4 _182 = _170;
    _182.x = _159.x;
    _182.y = _159.y;
    gl_Position = _182;
    v_TEXCOORD0 = a_TEXCOORD0;
    v_TEXCOORD1 = exp((-globals.fogDensity) * _170.z);
    gl_Position.z = 2.0 * gl_Position.z - gl_Position.w;
}

