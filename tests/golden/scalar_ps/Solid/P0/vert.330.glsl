#version 330

layout(std140) uniform Globals
{
    vec2 scroll;
    vec4 lantern_pixel_offset;
} globals;

layout(location = 0) in vec4 a_POSITION0;

void main()
{
    vec4 _60 = a_POSITION0;
    vec2 _91 = globals.lantern_pixel_offset.xy * (vec2(1.0, 0.9921875) * _60.w) + _60.xy;
    vec4 _101 = _60;
    _101.x = _91.x;
    _101.y = _91.y;
    gl_Position = _101;
    gl_Position.z = 2.0 * gl_Position.z - gl_Position.w;
}

