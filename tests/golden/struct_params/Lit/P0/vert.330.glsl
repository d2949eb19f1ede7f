#version 330

struct Light
{
    vec3 Position;
    float Radius;
    vec4 Color;
};

layout(std140) uniform Globals
{
    Light Lights[2];
    Light Key;
    float Ambient;
    layout(row_major) mat4 MatrixTransform;
    vec4 lantern_pixel_offset;
} globals;

layout(location = 8) in vec2 a_TEXCOORD0;
layout(location = 0) in vec4 a_POSITION0;
out vec2 v_TEXCOORD0;

mat4 spvWorkaroundRowMajor(mat4 wrap) { return wrap; }

void main()
{
    vec4 _158 = spvWorkaroundRowMajor(globals.MatrixTransform) * a_POSITION0;
    vec2 _148 = globals.lantern_pixel_offset.xy * (vec2(1.0, 0.9921875) * _158.w) + _158.xy;
    vec4 _161 = _158;
    _161.x = _148.x;
    _161.y = _148.y;
    gl_Position = _161;
    v_TEXCOORD0 = a_TEXCOORD0;
    gl_Position.z = 2.0 * gl_Position.z - gl_Position.w;
}

