#version 120

struct Light
{
    vec3 Position;
    float Radius;
    vec4 Color;
};

const float _62[3] = float[](0.25, 0.5, 0.25);
const vec3 _79[2] = vec3[](vec3(0.0), vec3(1.0, 0.0, 0.0));

uniform vec4 Globals[12];
void main()
{
    vec4 _167;
    _167 = (Globals[5] * Globals[4].w) + vec4(Globals[6].x);
    for (int _166 = 0; _166 < 2; )
    {
        _167 += ((Globals[_166 * 2 + 1] * _62[_166 + 1]) * (Globals[_166 * 2 + 0].w + _79[_166].x));
        _166++;
        continue;
    }
    gl_FragData[0] = _167;
}

