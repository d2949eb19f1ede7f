#version 330

layout(std140) uniform Globals
{
    layout(row_major) mat4 worldViewProj;
    vec4 specularColor;
    vec4 lantern_pixel_offset;
} globals;

layout(location = 0) in vec4 a_POSITION0;
layout(location = 3) in vec4 a_COLOR0;
layout(location = 4) in vec4 a_COLOR1;
out vec4 v_COLOR0;
out vec4 v_COLOR1;
out float v_FOG0;

mat4 spvWorkaroundRowMajor(mat4 wrap) { return wrap; }

void main()
{
    vec4 _201 = spvWorkaroundRowMajor(globals.worldViewProj) * a_POSITION0;
    vec2 _177 = globals.lantern_pixel_offset.xy * (vec2(1.0, 0.9921875) * _201.w) + _201.xy;
    vec4 _266 = _201;
    _266.x = _177.x;
    _266.y = _177.y;
    gl_Position = _266;
    v_COLOR0 = clamp(a_COLOR0 * 2.0, vec4(0.0), vec4(1.0));
    v_COLOR1 = clamp(a_COLOR1 * globals.specularColor, vec4(0.0), vec4(1.0));
    v_FOG0 = clamp(_201.z * 0.00999999977648258209228515625, 0.0, 1.0);
    gl_Position.z = 2.0 * gl_Position.z - gl_Position.w;
}

