#version 330

layout(std140) uniform Globals
{
    layout(row_major) mat4 World;
    vec4 lantern_pixel_offset;
} globals;

layout(location = 0) in vec4 a_POSITION0;
layout(location = 2) in vec3 a_NORMAL0;
out vec3 v_TEXCOORD0;

mat4 spvWorkaroundRowMajor(mat4 wrap) { return wrap; }

void main()
{
    vec4 _148 = spvWorkaroundRowMajor(globals.World) * a_POSITION0;
    vec2 _138 = globals.lantern_pixel_offset.xy * (vec2(1.0, 0.9921875) * _148.w) + _148.xy;
    vec4 _160 = _148;
    _160.x = _138.x;
    _160.y = _138.y;
    gl_Position = _160;
    v_TEXCOORD0 = (mat3x4(spvWorkaroundRowMajor(globals.World)[0], spvWorkaroundRowMajor(globals.World)[1], spvWorkaroundRowMajor(globals.World)[2]) * a_NORMAL0).xyz;
    gl_Position.z = 2.0 * gl_Position.z - gl_Position.w;
}

