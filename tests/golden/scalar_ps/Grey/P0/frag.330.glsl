#version 330

uniform sampler2D imageSampler;

in vec2 v_TEXCOORD0;
layout(location = 0) out vec4 o_COLOR0;

void main()
{
    o_COLOR0 = vec4(dot(texture(imageSampler, v_TEXCOORD0).xyz, vec3(0.300000011920928955078125, 0.589999973773956298828125, 0.10999999940395355224609375)), 0.0, 0.0, 1.0);
}

