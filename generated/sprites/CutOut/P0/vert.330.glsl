#version 330

layout(std140) uniform Globals
{
    vec4 spriteColor;
    vec2 spriteCenter;
    vec2 spriteRadius;
    float spriteOpacity;
    float glowSpread;
    vec4 skyTop;
    vec4 skyHorizon;
    layout(row_major) mat4 MatrixTransform;
    vec4 lantern_pixel_offset;
} globals;

layout(location = 3) in vec4 a_COLOR0;
layout(location = 8) in vec2 a_TEXCOORD0;
layout(location = 0) in vec4 a_POSITION0;
out vec4 v_COLOR0;
out vec2 v_TEXCOORD0;

mat4 spvWorkaroundRowMajor(mat4 wrap) { return wrap; }

void main()
{
    vec4 _164 = spvWorkaroundRowMajor(globals.MatrixTransform) * a_POSITION0;
    vec2 _150 = globals.lantern_pixel_offset.xy * (vec2(1.0, 0.9921875) * _164.w) + _164.xy;
    vec4 _167 = _164;
    _167.x = _150.x;
    _167.y = _150.y;
    gl_Position = _167;
    v_COLOR0 = clamp(a_COLOR0, vec4(0.0), vec4(1.0));
    v_TEXCOORD0 = a_TEXCOORD0;
    gl_Position.z = 2.0 * gl_Position.z - gl_Position.w;
}

