#version 330

layout(std140) uniform Globals
{
    layout(row_major) mat4 WorldViewProj;
    vec4 Tint;
    float VSIndices[4];
    float PSIndices[4];
    float lantern_ShaderIndex;
    vec4 lantern_pixel_offset;
} globals;

layout(location = 0) in vec4 a_POSITION0;

mat4 spvWorkaroundRowMajor(mat4 wrap) { return wrap; }

void main()
{
    vec4 _118 = spvWorkaroundRowMajor(globals.WorldViewProj) * a_POSITION0;
    vec2 _108 = globals.lantern_pixel_offset.xy * (vec2(1.0, 0.9921875) * _118.w) + _118.xy;
    vec4 _121 = _118;
    _121.x = _108.x;
    _121.y = _108.y;
    gl_Position = _121;
    gl_Position.z = 2.0 * gl_Position.z - gl_Position.w;
}

