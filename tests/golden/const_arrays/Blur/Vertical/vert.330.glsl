#version 330

layout(std140) uniform Globals
{
    vec2 texelSize;
    vec4 lantern_pixel_offset;
} globals;

layout(location = 0) in vec4 a_POSITION0;
layout(location = 8) in vec2 a_TEXCOORD0;
out vec2 v_TEXCOORD0;

void main()
{
    vec4 _81 = a_POSITION0;
    vec2 _151 = globals.lantern_pixel_offset.xy * (vec2(1.0, 0.9921875) * _81.w) + _81.xy;
    vec4 _162 = _81;
    _162.x = _151.x;
    _162.y = _151.y;
    gl_Position = _162;
    v_TEXCOORD0 = a_TEXCOORD0;
    gl_Position.z = 2.0 * gl_Position.z - gl_Position.w;
}

