#version 330

layout(std140) uniform Globals
{
    layout(row_major) mat4 worldViewProj;
    float lantern_useTint;
    float lantern_bandCount;
    vec3 tint;
    vec2 lantern_gridSize;
    vec4 palette[4];
    vec4 lantern_pixel_offset;
} globals;

layout(location = 0) in vec4 a_POSITION0;
layout(location = 2) in vec3 a_NORMAL0;
layout(location = 8) in vec2 a_TEXCOORD0;
out vec3 v_TEXCOORD0;
out vec2 v_TEXCOORD1;
ivec2 gridSize;

mat4 spvWorkaroundRowMajor(mat4 wrap) { return wrap; }

void main()
{
    gridSize = ivec2(globals.lantern_gridSize);
    vec4 _204 = spvWorkaroundRowMajor(globals.worldViewProj) * a_POSITION0;
    vec2 _189 = globals.lantern_pixel_offset.xy * (vec2(1.0, 0.9921875) * _204.w) + _204.xy;
    vec4 _242 = _204;
    _242.x = _189.x;
    _242.y = _189.y;
    gl_Position = _242;
    v_TEXCOORD0 = a_NORMAL0;
    v_TEXCOORD1 = a_TEXCOORD0 * vec2(gridSize);
    gl_Position.z = 2.0 * gl_Position.z - gl_Position.w;
}

