#version 330

struct Light
{
    vec3 Position;
    float Radius;
    vec4 Color;
};

const float _62[3] = float[](0.25, 0.5, 0.25);
const vec3 _79[2] = vec3[](vec3(0.0), vec3(1.0, 0.0, 0.0));

layout(std140) uniform Globals
{
    Light Lights[2];
    Light Key;
    float Ambient;
    layout(row_major) mat4 MatrixTransform;
    vec4 lantern_pixel_offset;
} globals;

layout(location = 0) out vec4 o_COLOR0;

void main()
{
    vec4 _167;
    _167 = (globals.Key.Color * globals.Key.Radius) + vec4(globals.Ambient);
    for (int _166 = 0; _166 < 2; )
    {
        _167 += ((globals.Lights[_166].Color * _62[_166 + 1]) * (globals.Lights[_166].Radius + _79[_166].x));
        _166++;
        continue;
    }
    o_COLOR0 = _167;
}

