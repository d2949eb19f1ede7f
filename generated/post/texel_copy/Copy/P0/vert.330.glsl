#version 330

layout(std140) uniform Globals
{
    vec2 halfPixel;
    vec4 lantern_pixel_offset;
} globals;

layout(location = 0) in vec3 a_POSITION0;
layout(location = 8) in vec2 a_TEXCOORD0;
out vec2 v_TEXCOORD0;

void main()
{
    vec4 _151 = vec4(a_POSITION0, 1.0);
    vec2 _137 = globals.lantern_pixel_offset.xy * vec2(1.0, 0.9921875) + _151.xy;
    vec4 _177 = _151;
    _177.x = _137.x;
    _177.y = _137.y;
    gl_Position = _177;
    v_TEXCOORD0 = a_TEXCOORD0 + globals.halfPixel;
    gl_Position.z = 2.0 * gl_Position.z - gl_Position.w;
}

