#version 330

layout(std140) uniform Globals
{
    layout(row_major) mat4 worldViewProj;
    vec4 specularColor;
    vec4 lantern_pixel_offset;
} globals;

layout(location = 0) in vec4 a_POSITION0;
layout(location = 3) in vec4 a_COLOR0;
out vec4 v_COLOR0;

mat4 spvWorkaroundRowMajor(mat4 wrap) { return wrap; }

void main()
{
    vec4 _168 = spvWorkaroundRowMajor(globals.worldViewProj) * a_POSITION0;
    vec2 _154 = globals.lantern_pixel_offset.xy * (vec2(1.0, 0.9921875) * _168.w) + _168.xy;
    vec4 _231 = _168;
    _231.x = _154.x;
    _231.y = _154.y;
    gl_Position = _231;
    v_COLOR0 = a_COLOR0 * 2.0;
    gl_Position.z = 2.0 * gl_Position.z - gl_Position.w;
}

