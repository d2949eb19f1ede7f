#version 330

layout(std140) uniform Globals
{
    vec4 lantern_pixel_offset;
} globals;

layout(location = 0) in vec4 a_POSITION0;
out vec2 v_TEXCOORD0;

void main()
{
    vec4 _70 = a_POSITION0;
    vec2 _108 = globals.lantern_pixel_offset.xy * (vec2(1.0, 0.9921875) * _70.w) + _70.xy;
    vec4 _118 = _70;
    _118.x = _108.x;
    _118.y = _108.y;
    gl_Position = _118;
    v_TEXCOORD0 = vec2(0.25, 0.75);
    gl_Position.z = 2.0 * gl_Position.z - gl_Position.w;
}

