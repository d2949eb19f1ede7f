#version 330

const vec2 _61[5] = vec2[](vec2(-2.0, 0.0), vec2(-1.0, 0.0), vec2(0.0), vec2(1.0, 0.0), vec2(2.0, 0.0));
const float _80[5] = float[](0.0625, 0.25, 0.375, 0.25, 0.0625);

layout(std140) uniform Globals
{
    vec2 texelSize;
    vec4 lantern_pixel_offset;
} globals;

uniform sampler2D sourceSampler;

in vec2 v_TEXCOORD0;
layout(location = 0) out vec4 o_COLOR0;

void main()
{
    vec4 _159;
    _159 = vec4(0.0);
    for (int _158 = 0; _158 < 5; )
    {
        _159 += (texture(sourceSampler, _61[_158] * globals.texelSize + v_TEXCOORD0) * _80[_158]);
        _158++;
        continue;
    }
    o_COLOR0 = _159 * 1.0;
}

