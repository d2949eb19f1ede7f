#version 300 es

layout(std140) uniform Globals
{
    layout(row_major) mat4 worldViewProj;
    vec4 specularColor;
} globals;

layout(location = 0) in vec4 a_POSITION0;
layout(location = 3) in vec4 a_COLOR0;
layout(location = 4) in vec4 a_COLOR1;
out vec4 v_COLOR0;
out vec4 v_COLOR1;
out float v_FOG0;

highp mat4 spvWorkaroundRowMajor(highp mat4 wrap) { return wrap; }
mediump mat4 spvWorkaroundRowMajorMP(mediump mat4 wrap) { return wrap; }

void main()
{
    vec4 _167 = spvWorkaroundRowMajor(globals.worldViewProj) * a_POSITION0;
    gl_Position = _167;
    v_COLOR0 = clamp(a_COLOR0 * 2.0, vec4(0.0), vec4(1.0));
    v_COLOR1 = clamp(a_COLOR1 * globals.specularColor, vec4(0.0), vec4(1.0));
    v_FOG0 = clamp(_167.z * 0.00999999977648258209228515625, 0.0, 1.0);
    gl_Position.z = 2.0 * gl_Position.z - gl_Position.w;
}

