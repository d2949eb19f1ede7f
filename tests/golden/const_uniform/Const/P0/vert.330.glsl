#version 330

layout(std140) uniform Globals
{
    layout(row_major) mat4 worldViewProj;
    vec4 highlight;
    float exposure;
    vec3 shadowTint;
    vec4 lantern_pixel_offset;
} globals;

layout(location = 0) in vec4 a_POSITION0;

mat4 spvWorkaroundRowMajor(mat4 wrap) { return wrap; }

void main()
{
    vec4 _105 = spvWorkaroundRowMajor(globals.worldViewProj) * a_POSITION0;
    vec2 _95 = globals.lantern_pixel_offset.xy * (vec2(1.0, 0.9921875) * _105.w) + _105.xy;
    vec4 _108 = _105;
    _108.x = _95.x;
    _108.y = _95.y;
    gl_Position = _108;
    gl_Position.z = 2.0 * gl_Position.z - gl_Position.w;
}

