#version 330

layout(std140) uniform Globals
{
    vec2 scroll;
    vec4 lantern_pixel_offset;
} globals;

layout(location = 0) in vec4 a_POSITION0;
layout(location = 8) in vec2 a_TEXCOORD0;
out vec2 v_TEXCOORD0;

void main()
{
    vec4 _79 = a_POSITION0;
    vec2 _131 = globals.lantern_pixel_offset.xy * (vec2(1.0, 0.9921875) * _79.w) + _79.xy;
    vec4 _145 = _79;
    _145.x = _131.x;
    _145.y = _131.y;
    gl_Position = _145;
    v_TEXCOORD0 = a_TEXCOORD0 + globals.scroll;
    gl_Position.z = 2.0 * gl_Position.z - gl_Position.w;
}

